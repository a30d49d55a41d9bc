/* Another vendor's participant without credentials: Eclipse Cyclone DDS with
 * the types idlc compiles from the project's idl/. It joins DOMAIN and, ROUNDS
 * times every PERIOD_MS, sends LAND, uploads a plan and injects an IMU sample
 * with the QoS the flight's readers ask for (mcq.command, mcq.latched,
 * mcq.imu). It prints how many readers each writer matched:
 *   matched command=N plan=N imu=N
 * usage: mcq_cyclone_intruder DOMAIN ROUNDS PERIOD_MS */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "mcq_mission.h"
#include "mcq_vehicle.h"

static dds_entity_t writer(dds_entity_t pp, const dds_topic_descriptor_t* desc, const char* name, int latched,
                           int deadline_s) {
  dds_entity_t topic = dds_create_topic(pp, desc, name, NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "cannot create topic %s: %s\n", name, dds_strretcode(-topic));
    exit(3);
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, latched ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, latched ? 1 : 64);
  if (deadline_s > 0) dds_qset_deadline(qos, DDS_SECS(deadline_s));
  dds_entity_t w = dds_create_writer(pp, topic, qos, NULL);
  dds_delete_qos(qos);
  if (w < 0) {
    fprintf(stderr, "cannot create writer %s: %s\n", name, dds_strretcode(-w));
    exit(3);
  }
  return w;
}

static int matchedMax(dds_entity_t w, int so_far) {
  dds_publication_matched_status_t st;
  if (dds_get_publication_matched_status(w, &st) != DDS_RETCODE_OK) return so_far;
  const int n = (int)st.total_count;
  return n > so_far ? n : so_far;
}

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s DOMAIN ROUNDS PERIOD_MS\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const int rounds = atoi(argv[2]);
  const int period_ms = atoi(argv[3]);
  dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "cannot create participant: %s\n", dds_strretcode(-pp));
    return 3;
  }
  dds_entity_t cmd_w = writer(pp, &mcq_msg_MissionCommand_desc, "mcq/mission/command", 0, 0);
  dds_entity_t plan_w = writer(pp, &mcq_msg_MissionPlan_desc, "mcq/mission/plan", 1, 0);
  dds_entity_t imu_w = writer(pp, &mcq_msg_ImuSample_desc, "mcq/vehicle/imu", 0, 1);
  int m_cmd = 0, m_plan = 0, m_imu = 0;
  for (int i = 0; i < rounds; ++i) {
    mcq_msg_MissionCommand c;
    memset(&c, 0, sizeof c);
    c.command_id = 5000u + (uint32_t)i;
    c.issuer = "cyclone-intruder";
    c.kind = mcq_msg_CMD_LAND;
    c.sequence_number = 5000u + (uint64_t)i;
    c.expires_t_ns = INT64_MAX;
    c.plan_id = "";
    dds_write(cmd_w, &c);

    mcq_msg_MissionPlan p;
    memset(&p, 0, sizeof p);
    p.plan_id = "cyclone-intruder-plan";
    p.version = 1u + (uint32_t)i;
    p.time_budget_s = 5.0;
    p.exploration.strategy = "incremental_frontier";
    p.world = "";
    p.vehicle = "";
    dds_write(plan_w, &p);

    mcq_msg_ImuSample s;
    memset(&s, 0, sizeof s);
    s.q_WB.w = 1.0;
    s.w_B.x = 40.0;
    s.valid = true;
    dds_write(imu_w, &s);

    m_cmd = matchedMax(cmd_w, m_cmd);
    m_plan = matchedMax(plan_w, m_plan);
    m_imu = matchedMax(imu_w, m_imu);
    dds_sleepfor(DDS_MSECS(period_ms));
  }
  printf("matched command=%d plan=%d imu=%d\n", m_cmd, m_plan, m_imu);
  fflush(stdout);
  dds_delete(pp);
  return 0;
}
