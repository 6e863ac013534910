"""Scores against a bag's ground truth: floor (P, R, A1, A2, AR), doors and sectors."""
