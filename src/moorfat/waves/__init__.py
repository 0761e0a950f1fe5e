"""Waves and sites: the spectrum shapes (``shapes``), their periods (``periods``), spectra
on a grid and the sea state (``spectra``), wave synthesis (``synthesis``), scatter tables
(``table``, ``scatter``), the wave resource (``resource``) and the joint Hs-T model with
its IFORM contour (``contours``).
"""

from .synthesis import WaveComponents, WaveRecord, excitation_impulse_response, half_cosine_ramp, irregular_wave, read_wave_record, regular_wave, synthesize  # noqa: F401

__all__ = ['WaveComponents', 'WaveRecord', 'excitation_impulse_response', 'half_cosine_ramp', 'irregular_wave', 'read_wave_record', 'regular_wave', 'synthesize']
