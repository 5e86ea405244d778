"""Training, evaluation and benchmark scripts for the load-control agents."""

__all__: list[str] = []
