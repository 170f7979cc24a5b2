# No polish: the RL updates start from the actor as initialised, loaded or imitated.
kind: none
