# Layer study: not yet written.
