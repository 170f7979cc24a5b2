# No imitation: the actor starts as initialised (or from agent.init_policy).
kind: none
