"""Camera models, the floor frame, the floor area rays cover and projection tables (pure numpy)."""
