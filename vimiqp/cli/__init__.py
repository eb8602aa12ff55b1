"""The ``vimiqp`` command line: one module per subcommand, all thin."""
