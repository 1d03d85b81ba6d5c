"""What the learner chooses with: question selectors, learned weights, the read-out's calibration."""
