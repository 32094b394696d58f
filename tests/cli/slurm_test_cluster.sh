# A real single-node Slurm for the tests that need one (slurm_cluster_test.sh, slurm_mpi_test.sh),
# sourced by them: start_slurm_cluster starts munged, slurmctld and slurmd as root without systemd,
# from a slurm.conf generated in a temporary folder ($tmp) that holds every state, spool, pid, log
# and socket path, exports SLURM_CONF, and sets an EXIT trap that cancels the cluster's jobs and
# stops the daemons by their process ids, passed or not. Where they cannot be started (not root,
# Slurm or munge not installed, a daemon that does not come up) it calls skip (exit 77). The test
# defines skip, fail and step (its messages) and sets test_name before calling it.

# Waits up to LIMIT seconds for COMMAND to succeed.
wait_for() {
  local limit="$1" what="$2" end=$((SECONDS + $1))
  shift 2
  until "$@"; do
    [ "$SECONDS" -lt "$end" ] || fail "waited $limit s for $what"
    sleep 0.2
  done
}

start_slurm_cluster() {
  [ "$(id -u)" -eq 0 ] || skip "munged, slurmctld and slurmd are started as root (run as root)"
  for tool in munged mungekey runuser slurmctld slurmd sbatch squeue sinfo scontrol scancel sacct; do
    command -v "$tool" > /dev/null ||
      skip "$tool is not installed (apt-get install slurm-wlm munge, as setup.sh does)"
  done
  getent passwd munge > /dev/null || skip "no user munge (Debian's munge package makes it)"
  # The Slurm settings of a calling environment (a CI job inside an allocation) stay out.
  while read -r name; do unset "$name"; done < <(compgen -e | grep -E '^(SLURM|SBATCH|SALLOC)_' || true)

  tmp="$(mktemp -d /tmp/vsopt-slurm.XXXXXX)"
  chmod 755 "$tmp" # munged runs as user munge and reaches its own folder through this one
  mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/log"
  chown munge:munge "$tmp/munge"
  chmod 755 "$tmp/munge" # munged wants its socket's folder searchable by all

  # The pid of a daemon from its pid file, "" before the daemon wrote it.
  daemon_pid() { cat "$tmp/$1.pid" 2> /dev/null || true; }
  # SIGTERM to the daemons this test started, by pid (checked against the program's name, so that a
  # pid reused since is left alone); SIGKILL to any still there 10 s later.
  stop_daemons() {
    local name pid alive pids=()
    for name in slurmd slurmctld munge/munged; do
      pid="$(daemon_pid "$name")"
      [ -n "$pid" ] && [ "$(cat "/proc/$pid/comm" 2> /dev/null)" = "${name#*/}" ] || continue
      kill "$pid" 2> /dev/null && pids+=("$pid")
    done
    for _ in $(seq 50); do
      alive=()
      for pid in "${pids[@]}"; do kill -0 "$pid" 2> /dev/null && alive+=("$pid"); done
      [ "${#alive[@]}" -eq 0 ] && return 0
      sleep 0.2
    done
    echo "$test_name: pids ${alive[*]} did not stop on SIGTERM in 10 s: SIGKILL" >&2
    kill -9 "${alive[@]}" 2> /dev/null || true
  }
  cleanup() {
    local status=$?
    if [ -n "$(daemon_pid slurmctld)" ]; then
      # The jobs first (all of this private cluster are the test's), so that no job step
      # outlives its slurmd.
      scancel --quiet "--user=$(id -un)" 2> /dev/null || true
      for _ in $(seq 50); do
        [ -z "$(squeue -h -o %i 2> /dev/null)" ] && break
        sleep 0.2
      done
    fi
    stop_daemons
    if [ "$status" -eq 0 ] || [ "$status" -eq 77 ]; then
      [ "$status" -eq 0 ] || tail -n 20 "$tmp"/log/*.log "$tmp"/munge/munged.log 2> /dev/null >&2 || true
      rm -rf "$tmp"
    else
      echo "$test_name: the cluster's folder (configuration, logs, results) kept: $tmp" >&2
      tail -n 20 "$tmp"/log/*.log >&2 2> /dev/null || true
    fi
    exit "$status"
  }
  trap cleanup EXIT


  # munge: a key of its own in the temporary folder, munged as user munge (Debian's unit does so).
  runuser -u munge -- mungekey --create --keyfile="$tmp/munge/munge.key"
  runuser -u munge -- munged --socket="$tmp/munge/munge.socket" --key-file="$tmp/munge/munge.key" \
    --log-file="$tmp/munge/munged.log" --pid-file="$tmp/munge/munged.pid" \
    --seed-file="$tmp/munge/munged.seed" ||
    skip "munged did not start: $(tail -n 1 "$tmp/munge/munged.log" 2> /dev/null)"
  munge -S "$tmp/munge/munge.socket" -n | unmunge -S "$tmp/munge/munge.socket" > /dev/null ||
    skip "munged does not answer on its socket"

  # Two free TCP ports, so that this cluster meets no other on the machine.
  read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
  host="$(hostname -s)"
  export SLURM_CONF="$tmp/slurm.conf"
  : > "$tmp/plugstack.conf"
  # jobcomp/filetxt keeps a record of every job that ended, which `sacct --completion` reads
  # without slurmdbd and its database. cred_expire is also how long a requeued job waits before it
  # may start again (120 s by default, 5 s here). The scheduler loops every second, not every 30/60 s.
  cat > "$SLURM_CONF" << CONF
ClusterName=vsopt-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket,cred_expire=5
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
PlugStackConfig=$tmp/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
KillWait=5
MinJobAge=3600
SchedulerParameters=sched_interval=1,bf_interval=1
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$tmp/log/jobcomp.txt
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  slurmctld -f "$SLURM_CONF" || skip "slurmctld did not start: $(tail -n 1 "$tmp/log/slurmctld.log")"
  slurmd -f "$SLURM_CONF" || skip "slurmd did not start: $(tail -n 1 "$tmp/log/slurmd.log")"
  node_idle() { [ "$(sinfo -h -n "$host" -o %T 2> /dev/null)" = idle ]; }
  for _ in $(seq 150); do
    node_idle && break
    sleep 0.2
  done
  node_idle || skip "the node did not come up idle in 30 s: $(tail -n 2 "$tmp/log/slurmd.log")"
  step "cluster up: slurmctld $(daemon_pid slurmctld), slurmd $(daemon_pid slurmd)," \
    "munged $(daemon_pid munge/munged), node $host with $(nproc) CPUs"
}
