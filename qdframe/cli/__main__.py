"""``python -m qdframe.cli``: the ``qdframe`` command."""

import sys

from qdframe.cli.main import main

sys.exit(main())
