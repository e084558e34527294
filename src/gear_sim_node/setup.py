from setuptools import find_packages, setup

package_name = "gear_sim_node"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="drivetrain-twin maintainers",
    maintainer_email="maintainers@drivetrain-twin.dev",
    description="ROS 2 node of the 6-DOF spur gear pair with time-varying mesh stiffness and tooth faults, "
                "published as accelerometer streams.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["gear_sim_node = gear_sim_node.node:main"]},
)
