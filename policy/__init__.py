"""mta-rl policy package (built in later issues; see DESIGN.md)."""
