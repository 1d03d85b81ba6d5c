"""The robot-facing application: the store, the question session, instruction grounding,
the HTTP API and the map."""
