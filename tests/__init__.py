"""The tests, laid out like the package: tests/<stage>/ holds the tests of vimiqp/<stage>/.

Shared helpers are modules of this package, imported as ``tests.scenes`` and so on (the
repository root is on sys.path: pyproject.toml's pytest ``pythonpath``)."""

import vimiqp  # noqa: F401  (before numpy: pins its kernels, vimiqp.numerics)
