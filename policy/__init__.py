"""mta-rl policy: the driving env over the World, the paper's reward, SAC training and baseline agents.

``env`` (DrivingEnv, EnvConfig, Termination), ``reward`` (RewardConfig and the six terms), ``agents``
(Agent protocol, expert / CAL rule-based / random / SAC, load_agent), ``safety`` (shield on the
observed affordances), ``error_model`` (perception errors for ``noisy`` observations), ``train``
(SB3 / SBX SAC, resumable), ``quick_eval`` / ``demo`` / ``cli`` (``mtarl-policy``). See policy/README.md.
"""
