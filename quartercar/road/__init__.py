"""Road excitation: ISO 8608 spectra with the tyre's enveloping filter, and road
profiles (random realisations and measured ones)."""

from quartercar.road.profiles import RoadProfile, random_profile
from quartercar.road.spectrum import (
    OMEGA0,
    height_variance,
    spatial_band,
    spatial_psd,
    temporal_band,
    temporal_psd,
    tyre_filter,
)

__all__ = [
    "OMEGA0",
    "RoadProfile",
    "height_variance",
    "random_profile",
    "spatial_band",
    "spatial_psd",
    "temporal_band",
    "temporal_psd",
    "tyre_filter",
]
