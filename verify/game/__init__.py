"""The game for given parameters: the singular surfaces, the partition, the synthesis of optimal play, the strategies.

The players' interfaces (what the simulators call) are the protocols of :mod:`verify.game.protocols`:
:class:`Pursuer`, :class:`Evader` (realized as a :class:`FeedbackEvader` or an :class:`OpenLoopEvader`)
and :class:`SpeedSchedule`; the strategies of :mod:`verify.game.strategies` implement them.
"""
from .partition import Classification, Partition, Region
from .protocols import Evader, FeedbackEvader, OpenLoopEvader, Pursuer, SpeedSchedule
from .strategies import (BandedPartitionStrategy, ConstantSpeed, DegradingSpeed, EvaderStrategy,
                         InstantaneousPartitionStrategy, PartitionStrategy, PursuitStrategy, StraightLineEvader,
                         SwitchingSpeed)
from .surfaces import SingularSurfaces
from .synthesis import Synthesis, ValueField

__all__ = ["Classification", "Partition", "Region", "SingularSurfaces", "Synthesis", "ValueField", "PartitionStrategy",
           "BandedPartitionStrategy", "PursuitStrategy", "InstantaneousPartitionStrategy",
           "EvaderStrategy", "StraightLineEvader", "ConstantSpeed", "SwitchingSpeed", "DegradingSpeed",
           "Pursuer", "Evader", "FeedbackEvader", "OpenLoopEvader", "SpeedSchedule"]
