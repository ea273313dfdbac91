# Layer objective: not yet written.
