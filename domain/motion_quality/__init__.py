"""Quality-time tables of manipulation: planning quality q_M (eq. 7.1) and execution-speed quality q_E (eq. 7.2-7.11)."""
