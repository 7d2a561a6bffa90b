"""Subcommands of the ``ricecal`` command line.

Each module here defines ``NAME`` (the subcommand), ``HELP`` (one line), ``configure(parser)``
(adds its arguments to an ``argparse`` parser) and ``run(args) -> int`` (the exit code). The
command line discovers them, so adding a subcommand means adding a module, nothing else.
"""
