"""``vimiqp --version`` names the version the package and its installed metadata carry."""

from __future__ import annotations

import importlib.metadata

from click.testing import CliRunner

import vimiqp
from vimiqp.cli.main import cli


def test_version_is_the_packages_and_the_installed_metadatas() -> None:
    result = CliRunner().invoke(cli, ["--version"])
    assert result.exit_code == 0, result.output
    assert result.output == f"vimiqp, version {vimiqp.__version__}\n"
    # pyproject.toml reads the version from vimiqp.__version__: one place, never two.
    assert importlib.metadata.version("vimiqp") == vimiqp.__version__
