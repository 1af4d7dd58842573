"""``python -m artlang_warp.train``: train the grounding and endpoint weights (see ``pipeline``)."""

from .pipeline import main

raise SystemExit(main())
