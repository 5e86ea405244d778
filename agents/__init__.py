"""Controllers of the load resistance, all behind one SB3-style ``predict`` interface."""

__all__: list[str] = []
