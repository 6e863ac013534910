"""Rig simulator: scenes, sensors and bag writing for the regression bags."""
