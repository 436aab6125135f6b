"""Verification cases: one literate file per case (see framework.py)."""
