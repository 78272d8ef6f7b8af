"""The LLM planner's wing: the planner itself (planner.py), its prompt, reading a model's reply, the GBNF
grammar that constrains a server's decoding, and the kinds of OpenAI-compatible server it talks to."""
