"""A run's notes: what was assumed, disagreed on or only claimed by the model, kept with its result.

Revision ID: 0003_run_notes
Revises: 0002_idempotency_keys
Create Date: 2025-01-03
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0003_run_notes"
down_revision = "0002_idempotency_keys"
branch_labels = None
depends_on = None


def upgrade() -> None:
    # nullable and without a default: runs stored before this revision read back as no notes (repository)
    op.add_column("runs", sa.Column("notes", sa.JSON(), nullable=True))


def downgrade() -> None:
    # a plain ALTER TABLE ... DROP COLUMN (SQLite 3.35+), not a batch copy: recreating runs on SQLite (foreign
    # keys on) would delete every run's candidates and events and unlink its messages
    op.drop_column("runs", "notes")
