"""The deepbots CartPole tutorial in both schemes, continuous action."""
