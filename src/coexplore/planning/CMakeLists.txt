# Layer planning: not yet written.
