"""Scores against a bag's ground truth: floor (P, R, A1, A2, AR), doors, sectors and grid; case.py scores a case."""
