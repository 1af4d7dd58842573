"""artlang_warp."""
