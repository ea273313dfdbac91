# Layer sim: not yet written.
