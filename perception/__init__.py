"""mta-rl perception: TransFuser-style multi-modal affordance network, training and benchmark reports."""
