"""The learner: its settings, its state and the steps that change it."""
