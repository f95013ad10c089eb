#!/usr/bin/env bash
# A throw-away PostgreSQL server for the catalogue's tests (DESIGN.md section 4).
#
#   pg_test_server.sh start DIR   start a fresh cluster (stopping one left by an earlier run); its data and
#                                 socket go in a /tmp folder that DIR/cluster names
#   pg_test_server.sh stop DIR    stop it and remove DIR and the cluster; never fails
#
# start writes:
#   DIR/server.env  PGHOST_DIR=<unix socket folder>, PGPORT=<tcp port>, PGUSER=lithoscan
#   DIR/url         postgresql://lithoscan@localhost:PORT/postgres?host=SOCKETDIR
# The superuser `lithoscan` logs in without a password over the unix socket; the role
# `lithoscan_pw` (password `secret`, LOGIN CREATEDB) is for password tests over TCP on 127.0.0.1.
#
# initdb refuses to run as root and CI runs the tests as root, so as root the cluster belongs to
# the `postgres` system user of Debian's postgresql-15 package; as anyone else it is the caller's.
# Set LITHOSCAN_PG_BIN to use binaries other than the newest /usr/lib/postgresql/*/bin.
set -euo pipefail

usage() {
  echo "usage: $0 start|stop DIR" >&2
  exit 2
}
[[ $# -eq 2 ]] || usage
action=$1
dir=$2
[[ -n "$dir" && "$dir" != "/" ]] || usage
# Absolute, because postgres resolves the socket folder and the data folder on its own.
dir=$(realpath -m -- "$dir")

find_pg_bin() {
  if [[ -n "${LITHOSCAN_PG_BIN:-}" ]]; then
    echo "$LITHOSCAN_PG_BIN"
    return
  fi
  local candidate newest
  # sort -V: with 9.6 and 15 installed the glob order would pick 9.6.
  newest=$(for candidate in /usr/lib/postgresql/*/bin; do
             if [[ -x "$candidate/initdb" ]]; then echo "$candidate"; fi
           done | sort -V | tail -n 1)
  if [[ -z "$newest" ]] && command -v initdb >/dev/null 2>&1; then
    newest=$(dirname -- "$(command -v initdb)")
  fi
  if [[ -z "$newest" ]]; then
    echo "pg_test_server: no PostgreSQL server binaries found: run scripts/install-deps.sh" \
         "(Debian package postgresql-15) or set LITHOSCAN_PG_BIN" >&2
    exit 1
  fi
  echo "$newest"
}

# The cluster (data folder, unix socket, logs) lives in a folder of its own under /tmp, named in
# DIR/cluster: a build folder may be too deep for a socket path (sockaddr_un holds 107 bytes) or
# under a home folder that the postgres user cannot enter. DIR keeps only what the tests read.
cluster_of() {
  if [[ -f "$dir/cluster" ]]; then cat -- "$dir/cluster"; fi
}

# Runs a server-side command as the cluster's owner. The command runs from the cluster folder,
# because postgres' tools complain when they cannot enter the caller's working folder (/root).
as_owner() {
  if [[ $EUID -eq 0 ]]; then
    (cd "$cluster" && runuser -u postgres -- "$@")
  else
    (cd "$cluster" && "$@")
  fi
}

# Stops a server left in DIR, if any. Tolerates every kind of leftover: no DIR, no cluster,
# a cluster that is not running, a stale postmaster.pid.
stop_server() {
  local bin=$1 cluster
  cluster=$(cluster_of)
  [[ -n "$cluster" && -d "$cluster" ]] || return 0
  if [[ -f "$cluster/data/postmaster.pid" ]]; then
    if ! as_owner "$bin/pg_ctl" -D "$cluster/data" -m fast -w -t 20 stop >/dev/null 2>&1; then
      as_owner "$bin/pg_ctl" -D "$cluster/data" -m immediate -w -t 10 stop >/dev/null 2>&1 || true
    fi
  fi
  rm -rf -- "$cluster"
}

# Percent-encodes a URL query value; '/' stays readable (libpq accepts it raw in host=).
url_encode() {
  local s=$1 out="" c i
  local LC_ALL=C
  for ((i = 0; i < ${#s}; i++)); do
    c=${s:i:1}
    case "$c" in
      [A-Za-z0-9._~/-]) out+=$c ;;
      *) printf -v c '%%%02X' "'$c"; out+=$c ;;
    esac
  done
  echo "$out"
}

# True when something already listens on 127.0.0.1:PORT. Only a hint (the port can be taken
# between this check and the server's bind): the retry loop in start is what makes it safe.
port_busy() {
  command -v ss >/dev/null 2>&1 || return 1
  [[ -n "$(ss -Htan "( sport = :$1 )" 2>/dev/null)" ]]
}

start() {
  local bin
  bin=$(find_pg_bin)

  if [[ $EUID -eq 0 ]] && ! id -u postgres >/dev/null 2>&1; then
    echo "pg_test_server: running as root needs the 'postgres' system user (initdb refuses root);" \
         "install Debian's postgresql-15 package" >&2
    exit 1
  fi

  stop_server "$bin"
  rm -rf -- "$dir"
  mkdir -p -- "$dir"
  local cluster
  cluster=$(mktemp -d /tmp/lithoscan-pg.XXXXXX)
  echo "$cluster" >"$dir/cluster"
  if [[ $EUID -eq 0 ]]; then
    chown postgres: "$cluster"
  fi

  # Local connections are trusted (the socket is mode 0700: only its owner and root reach it); TCP
  # needs a password so that the password tests mean something. initdb's --auth-host=scram-sha-256
  # would insist on a superuser password, so the cluster is made with trust and pg_hba.conf is
  # written below.
  # --no-sync: the cluster is thrown away, and syncing is most of initdb's time.
  if ! as_owner "$bin/initdb" -D "$cluster/data" -U lithoscan -A trust -E UTF8 --locale=C.UTF-8 \
        --no-sync --no-instructions >"$cluster/initdb.log" 2>&1; then
    echo "pg_test_server: initdb failed:" >&2
    cat "$cluster/initdb.log" >&2
    exit 1
  fi
  as_owner tee "$cluster/data/pg_hba.conf" >/dev/null <<'EOF'
# Written by tests/support/pg_test_server.sh.
local all all                trust
host  all all 127.0.0.1/32   scram-sha-256
EOF
  # Tuned for short-lived tests, not for durability. The port is given on the command line
  # because it changes between attempts.
  as_owner tee -a "$cluster/data/postgresql.conf" >/dev/null <<EOF

# Test settings (tests/support/pg_test_server.sh)
listen_addresses = '127.0.0.1'
unix_socket_directories = '$cluster'
unix_socket_permissions = 0700
max_connections = 50
shared_buffers = 16MB
fsync = off
synchronous_commit = off
full_page_writes = off
logging_collector = off
log_min_messages = warning
EOF

  local port="" candidate
  for _ in 1 2 3 4 5 6 7 8 9 10; do
    candidate=$(( 20000 + (RANDOM * 32768 + RANDOM) % 40001 ))
    port_busy "$candidate" && continue
    # -l: the server's own log goes to a file; a failed bind (port taken meanwhile) shows up as
    # pg_ctl failing, and the next attempt picks another port.
    if as_owner "$bin/pg_ctl" -D "$cluster/data" -l "$cluster/server.log" -o "-p $candidate" \
         -w -t 30 start >/dev/null 2>&1; then
      port=$candidate
      break
    fi
  done
  if [[ -z "$port" ]]; then
    echo "pg_test_server: could not start the server after 10 attempts; its log:" >&2
    cat "$cluster/server.log" >&2 2>/dev/null || true
    stop_server "$bin"
    exit 1
  fi

  if ! "$bin/psql" -X -q -h "$cluster" -p "$port" -U lithoscan -d postgres -v ON_ERROR_STOP=1 \
         -c "CREATE ROLE lithoscan_pw LOGIN CREATEDB PASSWORD 'secret'" >/dev/null; then
    echo "pg_test_server: could not create the role lithoscan_pw" >&2
    stop_server "$bin"
    exit 1
  fi

  # Written last, as temp file plus rename: a reader never sees a half-written file, and their
  # presence means the server is up.
  printf 'PGHOST_DIR=%s\nPGPORT=%s\nPGUSER=lithoscan\n' "$cluster" "$port" >"$dir/server.env.tmp"
  mv -f -- "$dir/server.env.tmp" "$dir/server.env"
  printf 'postgresql://lithoscan@localhost:%s/postgres?host=%s\n' "$port" "$(url_encode "$cluster")" \
    >"$dir/url.tmp"
  mv -f -- "$dir/url.tmp" "$dir/url"
  echo "PostgreSQL test server on port $port, socket in $cluster ($(cat "$dir/url"))"
}

stop() {
  local bin
  # Stopping must never fail, not even without PostgreSQL installed.
  if bin=$(find_pg_bin 2>/dev/null); then
    stop_server "$bin"
  fi
  rm -rf -- "$dir"
  echo "PostgreSQL test server in $dir stopped"
}

case "$action" in
  start) start ;;
  stop) stop || true ;;
  *) usage ;;
esac
