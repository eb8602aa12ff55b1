"""Entry point of the ``vimiqp`` command: the click group and its subcommands."""

from __future__ import annotations

import click

from vimiqp import __version__


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="vimiqp")
def cli() -> None:
    """Plan how point fingers push a polygonal object from a start to a goal pose (VI-MIQP)."""


def _register() -> None:
    for module_name in ("validate", "roadmap", "plan", "contacts", "verify", "render", "batch",
                        "bench", "simulate"):
        try:
            module = __import__(f"vimiqp.cli.{module_name}", fromlist=[module_name])
        except ModuleNotFoundError as exc:
            if exc.name != f"vimiqp.cli.{module_name}":
                raise
            continue  # subcommand not built yet
        cli.add_command(getattr(module, module_name))


_register()
