"""Symbol grounding of the shoring robot (thesis 4.3): abstract positions to poses, and back."""
