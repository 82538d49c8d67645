"""One small runner per system; each turns a ProblemSpec and a time limit into routes of stop labels."""
