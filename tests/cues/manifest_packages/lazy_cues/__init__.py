"""A good cue package: tests check that discovery leaves it out of sys.modules."""
