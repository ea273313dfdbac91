# Layer io: not yet written.
