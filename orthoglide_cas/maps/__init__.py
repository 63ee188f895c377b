"""Accuracy over a workspace: maps, placement of a path, distributed evaluation."""
