// map subcommand: written with the io layer.
