"""Analyses of a mechanism's solution sets: assembly modes and cuspidal changes."""
