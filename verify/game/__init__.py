"""The game for given parameters: the singular surfaces and the partition (issue 3 builds on these)."""
from .partition import Classification, Partition, Region
from .surfaces import SingularSurfaces

__all__ = ["Classification", "Partition", "Region", "SingularSurfaces"]
