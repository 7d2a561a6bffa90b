"""Allow ``python -m ricecal``."""

from ricecal.cli import main

raise SystemExit(main())
