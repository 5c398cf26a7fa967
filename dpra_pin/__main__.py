"""``python -m dpra_pin`` runs the ``dpra`` command line."""

import sys

from .cli.main import main

sys.exit(main())
