"""Reports of what the system did: the P/M/E timeline of a task."""
