"""mta-rl evaluation package (built in later issues; see DESIGN.md)."""
