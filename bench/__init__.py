"""Co-simulation bench of the GANN bimanual controller and the Baxter plant FMUs."""
