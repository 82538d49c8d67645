"""The OpenAI-compatible chat-completions client: deadlines, retries, budget, breaker and a log of every call."""

from app.llm.budget import LlmBudget
from app.llm.client import ChatClient, ChatResult, make_client
from app.llm.errors import LlmError

__all__ = ["ChatClient", "ChatResult", "LlmBudget", "LlmError", "make_client"]
