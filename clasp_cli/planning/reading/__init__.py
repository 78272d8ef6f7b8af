"""Reading an instruction: the words CLASP knows, the rules that turn them into an intent (garment, family,
fold requirements), and which task file an instruction asks for. Both planners read through here."""
