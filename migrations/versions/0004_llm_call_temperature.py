"""The temperature a model call was sampled at, stored with its prompt (the population refinement sets one).

Revision ID: 0004_llm_call_temperature
Revises: 0003_run_notes
Create Date: 2026-12-24
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0004_llm_call_temperature"
down_revision = "0003_run_notes"
branch_labels = None
depends_on = None


def upgrade() -> None:
    # nullable, no default: calls stored before this revision, and calls that set none, used the server's default
    op.add_column("llm_calls", sa.Column("temperature", sa.Float(), nullable=True))


def downgrade() -> None:
    # a plain DROP COLUMN (SQLite 3.35+): nothing references llm_calls' columns
    op.drop_column("llm_calls", "temperature")
