//! The stack against the simulator in lockstep: the simulation advances one camera period per
//! radio packet, so the game runs as fast as the stack computes. An observer subscribed to the
//! stack's world frames watches the game progress and our robots obey the referee.

use domain::debug::{Role, StrategyDebug};
use domain::{Situation, World};
use integration_tests::{config_text, Stack};
use ipc_types::{StrategyDebugFrame, Topic, WorldFrame};

/// Worlds of at least 20 simulated seconds: one world per camera period at 60 Hz.
const WORLDS: usize = 25 * 60;

fn preparing(w: &World) -> bool {
    matches!(w.game.situation, Situation::PrepareKickoff { .. })
}

#[test]
fn a_lockstep_game_progresses_and_the_referee_is_obeyed() {
    let name = "it_lockstep";
    let text = config_text(name, &[]).replace("[simulator]\n", "[simulator]\nlockstep = true\n");

    // The observer subscribes before the stack starts, so that it sees the game from the first
    // world on (in lockstep the first kickoff is over in a fraction of a second).
    let (ready_tx, ready_rx) = std::sync::mpsc::channel();
    let observer = std::thread::spawn(move || {
        let node = runtime::open_node("observer", &format!("ssl_{name}_")).unwrap();
        let worlds = runtime::subscribe_on::<WorldFrame>(&node, Topic::World).unwrap();
        let debugs = runtime::subscribe_on::<StrategyDebugFrame>(&node, Topic::StrategyDebug).unwrap();
        ready_tx.send(()).unwrap();
        let mut seen: Vec<World> = Vec::with_capacity(WORLDS);
        let mut decisions: Vec<StrategyDebug> = Vec::new();
        // A stack that died would leave the observer waiting for ever.
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(300);
        while seen.len() < WORLDS {
            assert!(
                std::time::Instant::now() < deadline,
                "only {} worlds within 300 s",
                seen.len()
            );
            worlds.drain(|f| {
                if f.stale == 0 {
                    seen.push(World::from(f));
                }
            });
            debugs.drain(|f| decisions.push(StrategyDebug::from(f)));
            node.wait(std::time::Duration::from_micros(200))
                .expect("not interrupted");
        }
        (seen, decisions)
    });
    ready_rx.recv().unwrap();
    let stack = Stack::start_config(name, &text, 600.0, &[]);
    let (seen, decisions) = observer.join().expect("observer");
    stack.stop();

    // Strategy published what it decided beside its plans: one goalkeeper, every role held
    // by a robot of ours, and an attacker once the ball is in play.
    assert!(decisions.len() > 100, "{} strategy debug frames", decisions.len());
    let ours: Vec<u8> = seen.last().expect("worlds").ours.iter().map(|r| r.id).collect();
    for d in decisions.iter().filter(|d| !d.roles.is_empty()) {
        let keepers = d.roles.iter().filter(|(_, r)| *r == Role::Goalkeeper).count();
        assert!(keepers <= 1, "{:?}", d.roles);
        assert!(
            d.roles.iter().all(|(id, _)| ours.contains(id)),
            "{:?} of {ours:?}",
            d.roles
        );
    }
    assert!(
        decisions
            .iter()
            .any(|d| d.roles.iter().any(|(_, r)| *r == Role::Attacker)),
        "no attacker in any decision"
    );

    // The game moves from a kickoff preparation to play.
    let prepare = seen.iter().position(preparing).expect("a kickoff is prepared");
    let started = prepare
        + seen[prepare..]
            .iter()
            .position(|w| matches!(w.game.situation, Situation::Kickoff { .. } | Situation::Play))
            .expect("the kickoff is taken");

    // During the preparation our robots keep the STOP speed limit; when the kickoff is given,
    // they stand in our half and off the ball.
    let mut kickoffs = 0;
    for pair in seen.windows(2) {
        let (w, next) = (&pair[0], &pair[1]);
        if !preparing(w) {
            continue;
        }
        for r in &w.ours {
            assert!(
                r.vel.norm() < 1.6,
                "robot {} faster than the STOP limit: {:?}",
                r.id,
                r.vel
            );
        }
        if preparing(next) {
            continue;
        }
        let ball = w.ball.map_or(domain::Vec2::zeros(), |b| b.pos);
        for r in &w.ours {
            assert!(
                r.pos.x < 0.1,
                "robot {} in their half at the kickoff: {:?}",
                r.id,
                r.pos
            );
        }
        // The rules let one robot of the kicking team approach the ball; nobody else, and
        // nobody of the defending team, comes near it.
        let near: Vec<u8> = w
            .ours
            .iter()
            .filter(|r| (r.pos - ball).norm() <= 0.4)
            .map(|r| r.id)
            .collect();
        let allowed = if matches!(w.game.situation, Situation::PrepareKickoff { ours: true }) {
            1
        } else {
            0
        };
        assert!(
            near.len() <= allowed,
            "robots {near:?} near the ball when the kickoff is given ({:?})",
            w.game.situation
        );
        kickoffs += 1;
    }
    assert!(kickoffs > 0, "a kickoff preparation ended within the run");
    // The kickoff ends once its ball is in play: the referee's NORMAL_START stays until the
    // next command, the worlds say normal play.
    let kickoff = &seen[started];
    let spot = kickoff.ball.expect("the ball at the kickoff").pos;
    let moved = seen[started..]
        .iter()
        .take_while(|w| w.game.command_counter == kickoff.game.command_counter)
        .find(|w| w.ball.is_some_and(|b| (b.pos - spot).norm() > 0.2))
        .expect("the kickoff is taken before the next command");
    assert_eq!(
        moved.game.situation,
        Situation::Play,
        "the ball moved from {spot:?} to {:?}",
        moved.ball
    );
    // In play, someone of ours gets to the ball.
    let touched = seen[started..].iter().any(|w| {
        w.ball
            .is_some_and(|b| w.ours.iter().any(|r| (r.pos - b.pos).norm() < 0.2))
    });
    assert!(touched, "our team went for the ball");
}
