#!/usr/bin/env bash
# Starts a throwaway PostgreSQL server on 127.0.0.1 for the world-store tests (catplan-db and
# `catplan db`), installing Debian's `postgresql` first if it is missing. Run as root (CI is);
# the server runs as the `postgres` user from a temporary directory with trust authentication.
# Prints the lines to export: CATPLAN_TEST_POSTGRES_URL (the tests read it) and
# CATPLAN_TEST_POSTGRES_DIR (for `pg_ctl stop`).
set -euo pipefail
if ! ls /usr/lib/postgresql/*/bin/pg_ctl >/dev/null 2>&1; then
  apt-get update -qq >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql >&2
fi
bin=$(ls -d /usr/lib/postgresql/*/bin | sort -V | tail -1)
port=${CATPLAN_TEST_POSTGRES_PORT:-55432}
# A port nothing listens on yet (another server, or an earlier run's, may hold the first).
while (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; do port=$((port + 1)); done
dir=$(mktemp -d /tmp/catplan-pg.XXXXXX)
chown postgres "$dir"
runuser -u postgres -- "$bin/initdb" -D "$dir/data" -A trust -U postgres >&2
runuser -u postgres -- "$bin/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w \
  -o "-p $port -k $dir -c listen_addresses=127.0.0.1 -c max_connections=200" start >&2
echo "CATPLAN_TEST_POSTGRES_URL=postgresql://postgres@127.0.0.1:$port/postgres"
echo "CATPLAN_TEST_POSTGRES_DIR=$dir"
