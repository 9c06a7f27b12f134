"""The game for given parameters: the singular surfaces, the partition, the synthesis of optimal play, the strategies."""
from .partition import Classification, Partition, Region
from .strategies import (BandedPartitionStrategy, ConstantSpeed, DegradingSpeed, EvaderStrategy, PartitionStrategy,
                         PursuitStrategy, SwitchingSpeed)
from .surfaces import SingularSurfaces
from .synthesis import Synthesis, ValueField

__all__ = ["Classification", "Partition", "Region", "SingularSurfaces", "Synthesis", "ValueField", "PartitionStrategy",
           "BandedPartitionStrategy", "PursuitStrategy",
           "EvaderStrategy", "ConstantSpeed", "SwitchingSpeed", "DegradingSpeed"]
