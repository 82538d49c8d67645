# One PostgreSQL, an API that migrates on start, and workers that scale:
#   ROUTEWRIGHT_API_KEY=... docker compose up --scale worker=3
# Workers start once the API is healthy (/readyz: database reachable and migrated). Every API and worker
# process sweeps expired leases on a timer, so a killed worker's run is requeued within 40 s (lease 30 s +
# sweep 10 s) and taken by the next free worker.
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
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/readyz', timeout=4)"]
      interval: 10s
      timeout: 5s
      start_period: 30s
      retries: 3
    restart: unless-stopped
    depends_on:
      postgres:
        condition: service_healthy
  worker:
    build: .
    command: ["python", "-m", "app", "worker"]
    environment:
      ROUTEWRIGHT_DATABASE_URL: postgresql://routewright:routewright@postgres:5432/routewright
    stop_grace_period: 30s
    restart: unless-stopped
    depends_on:
      api:
        condition: service_healthy
volumes:
  pgdata:
