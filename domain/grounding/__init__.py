"""Symbol grounding: truth values of ground atoms from perception (thesis 6.5, Fig. 6.2)."""
