"""Suite-wide settings: hypothesis draws the same examples in every run (derandomized), so a run
of `make test` is repeatable (every random source of the suite is seeded)."""

from hypothesis import settings

settings.register_profile("hyoka", derandomize=True, print_blob=True)
settings.load_profile("hyoka")
