"""The game for given parameters: the singular surfaces, the partition, the synthesis of optimal play, the strategies.

The players' interfaces (what the simulators call) are the protocols of :mod:`verify.paper.game.protocols`:
:class:`Pursuer`, :class:`Evader` (realized as a :class:`FeedbackEvader` or an :class:`OpenLoopEvader`)
and :class:`SpeedSchedule`; the strategies of :mod:`verify.paper.game.strategies` implement them.
"""
from verify.paper.game.partition import Classification, Partition, Region
from verify.paper.game.protocols import Evader, FeedbackEvader, OpenLoopEvader, Pursuer, SpeedSchedule
from verify.paper.game.strategies import (BandedPartitionStrategy, ConstantSpeed, DegradingSpeed, EvaderStrategy,
                         InstantaneousPartitionStrategy, PartitionStrategy, PursuitStrategy, StraightLineEvader,
                         SwitchingSpeed)
from verify.paper.game.surfaces import SingularSurfaces
from verify.paper.game.synthesis import Synthesis, ValueField

__all__ = ["Classification", "Partition", "Region", "SingularSurfaces", "Synthesis", "ValueField", "PartitionStrategy",
           "BandedPartitionStrategy", "PursuitStrategy", "InstantaneousPartitionStrategy",
           "EvaderStrategy", "StraightLineEvader", "ConstantSpeed", "SwitchingSpeed", "DegradingSpeed",
           "Pursuer", "Evader", "FeedbackEvader", "OpenLoopEvader", "SpeedSchedule"]
