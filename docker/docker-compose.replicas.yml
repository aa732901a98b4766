# Three flatcutd replicas on one Redis, behind nginx:
#   cd docker && docker-compose -f docker-compose.replicas.yml up --build -d      then http://localhost:8080
# Every replica reads the same queue (a Redis Stream), so any replica answers for any job, and the jobs
# of a replica that dies are run by another after FLATCUT_CLAIM_IDLE_S. More replicas:
# `--scale flatcutd=N`. docs/deployment.md says when to choose this over docker-compose.yml (one
# replica, jobs in its data folder) and what the Redis settings cost.
services:
  redis:
    image: redis:7.0
    # Every write on disk before Redis answers (appendfsync always), so that no job a replica has
    # acknowledged with 202 is lost to a crash of the machine; no RDB snapshots beside the AOF.
    command: ["redis-server", "--appendonly", "yes", "--appendfsync", "always", "--save", ""]
    volumes:
      - redis-data:/data
    expose:
      - "6379"
    restart: unless-stopped
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 3s
      retries: 5

  flatcutd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: flatcut:latest
    deploy:
      replicas: 3
    depends_on:
      redis:
        condition: service_healthy
    environment:
      FLATCUT_STORE: "redis://redis:6379/0"
      FLATCUT_RESULTS_DIR: "/var/lib/flatcut/results"   # results over 8 MiB, on the volume all replicas mount
      FLATCUT_LARGE_RESULT_KB: "8192"
      FLATCUT_CLAIM_IDLE_S: "30"        # a replica silent this long has its running jobs run by another
      FLATCUT_WORKERS: "0"              # one per core, in each replica
      FLATCUT_HTTP_THREADS: "0"
      FLATCUT_QUEUE_MAX: "1000"         # of the shared queue
      FLATCUT_MAX_BODY_MB: "64"
      FLATCUT_MAX_FACES: "2000000"
      FLATCUT_JOB_TIMEOUT_S: "600"
      FLATCUT_RESULT_TTL_S: "86400"
      FLATCUT_SYNC_TIMEOUT_S: "30"
      FLATCUT_SHUTDOWN_GRACE_S: "30"
      FLATCUT_API_KEYS: "${FLATCUT_API_KEYS:-}"
      FLATCUT_CORS_ORIGINS: "${FLATCUT_CORS_ORIGINS:-}"
    volumes:
      - flatcut-results:/var/lib/flatcut/results
    expose:
      - "8080"
    restart: unless-stopped
    stop_grace_period: 40s
    healthcheck:
      test: ["CMD-SHELL", "curl -fsS http://127.0.0.1:$${FLATCUT_PORT}/healthz"]
      interval: 10s
      timeout: 3s
      start_period: 15s
      retries: 3

  # The same nginx.conf as docker-compose.yml: Docker's DNS answers "flatcutd" with every replica's
  # address, and nginx, resolving the name at run time, starts each request's list of them at a random
  # one (moving on to the next for a GET whose replica refuses the connection).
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
  redis-data:
  flatcut-results:
