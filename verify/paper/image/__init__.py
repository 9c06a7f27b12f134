"""The omnidirectional camera (Section 6): the unified projection, physical mirrors, the image-based strategy."""
