"""mta-rl perception package (built in later issues; see DESIGN.md)."""
