"""Pictures of roadmaps and plans (matplotlib, Agg backend only; never a window)."""
