"""``python -m aes``: the ``aes`` command line (:mod:`aes.cli`)."""

import sys

from aes.cli import main

if __name__ == "__main__":  # pragma: no branch
    sys.exit(main())
