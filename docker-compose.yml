# One PostgreSQL, an API that migrates on start, and workers that scale:
#   ROUTEWRIGHT_API_KEY=... docker compose up --scale worker=3
services:
  postgres:
    image: postgres:16
    environment:
      POSTGRES_USER: routewright
      POSTGRES_PASSWORD: routewright
      POSTGRES_DB: routewright
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U routewright"]
      interval: 5s
      retries: 10
  api:
    build: .
    command: ["python", "-m", "app", "serve", "--host", "0.0.0.0", "--port", "8000", "--workers", "0"]
    environment:
      ROUTEWRIGHT_DATABASE_URL: postgresql://routewright:routewright@postgres:5432/routewright
      ROUTEWRIGHT_API_KEY: ${ROUTEWRIGHT_API_KEY:?set an API key to expose the service}
    ports:
      - "8000:8000"
    depends_on:
      postgres:
        condition: service_healthy
  worker:
    build: .
    command: ["python", "-m", "app", "worker"]
    environment:
      ROUTEWRIGHT_DATABASE_URL: postgresql://routewright:routewright@postgres:5432/routewright
    depends_on:
      api:
        condition: service_started
volumes:
  pgdata:
