"""Type aliases of the public signatures (PEP 484; numpy.typing). The aliases of the package's own
classes live next to them: AtmosphereLike (atmosphere.py), DirectionLike (sky.py), ProjectionLike
(projection.py), LutDescLike (attenuation.py), so that typing.get_type_hints() resolves them."""

import os
from typing import Sequence, Union

from numpy.typing import ArrayLike

PathLike = Union[str, os.PathLike]
RGBLike = Union[float, Sequence[float], ArrayLike]
ModelLike = Union[str, int]
SkyModelLike = Union[str, int]

__all__ = ["ArrayLike", "ModelLike", "PathLike", "RGBLike", "SkyModelLike"]
