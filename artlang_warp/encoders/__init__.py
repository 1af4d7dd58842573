"""Text encoders and vision-language models sharing one text space."""

from .text import HashingTextEncoder, MiniLMTextEncoder, TextEncoder, cache_dir, default_text_encoder

__all__ = ["TextEncoder", "MiniLMTextEncoder", "HashingTextEncoder", "default_text_encoder", "cache_dir"]
