"""Road excitation: ISO 8608 spectra with the tyre's enveloping filter, road
profiles (random realisations and measured ones), their readers, and the ISO 8608
classification and IRI of a measured profile."""

from quartercar.road.classify import Classification, classify, iso_class, profile_psd
from quartercar.road.iri import iri
from quartercar.road.profiles import RoadProfile, random_profile
from quartercar.road.readers import ProfileData, read_profile_data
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
    "Classification",
    "ProfileData",
    "RoadProfile",
    "classify",
    "height_variance",
    "iri",
    "iso_class",
    "profile_psd",
    "random_profile",
    "read_profile_data",
    "spatial_band",
    "spatial_psd",
    "temporal_band",
    "temporal_psd",
    "tyre_filter",
]
