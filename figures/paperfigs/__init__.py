"""Figures 2-11 of Pugnaloni & Barker (Physica A 2004) from an arches store database."""
