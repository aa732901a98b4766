# flatcut behind nginx:  cd docker && docker-compose up --build    (or `docker compose`, the plugin)
# then http://localhost:8080
# flatcutd is reached only through the proxy, which buffers uploads and caps connections per client in
# front of flatcutd's own limits (docs/api.md): body size, header and body timeouts, connections. Configuration is by
# FLATCUT_* variables (README, flatcutd --help); the proxy's client_max_body_size must match
# FLATCUT_MAX_BODY_MB.
services:
  flatcutd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: flatcut:latest
    environment:
      FLATCUT_WORKERS: "0"              # one per core
      FLATCUT_HTTP_THREADS: "0"         # two per core, plus one per worker
      FLATCUT_QUEUE_MAX: "1000"
      FLATCUT_MAX_BODY_MB: "64"
      FLATCUT_MAX_FACES: "2000000"
      FLATCUT_JOB_TIMEOUT_S: "600"
      FLATCUT_RESULT_TTL_S: "86400"
      FLATCUT_SYNC_TIMEOUT_S: "30"
      FLATCUT_SHUTDOWN_GRACE_S: "30"
      FLATCUT_API_KEYS: "${FLATCUT_API_KEYS:-}"          # set in the shell or an .env file
      FLATCUT_CORS_ORIGINS: "${FLATCUT_CORS_ORIGINS:-}"
    volumes:
      - flatcut-data:/var/lib/flatcut/data
    expose:
      - "8080"
    restart: unless-stopped
    stop_grace_period: 40s              # more than FLATCUT_SHUTDOWN_GRACE_S, so that the drain ends first
    healthcheck:
      # The container's own FLATCUT_PORT ($$ keeps compose from substituting it from the host's shell).
      test: ["CMD-SHELL", "curl -fsS http://127.0.0.1:$${FLATCUT_PORT}/healthz"]
      interval: 10s
      timeout: 3s
      start_period: 15s
      retries: 3

  proxy:
    image: nginx:1.22
    depends_on:
      flatcutd:
        condition: service_healthy
    ports:
      - "8080:80"
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    restart: unless-stopped
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1/healthz"]
      interval: 10s
      timeout: 3s
      retries: 3

volumes:
  flatcut-data:
