#version 120

uniform vec4 Globals[6];
uniform sampler2D SceneSampler;

varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = texture2D(SceneSampler, v_TEXCOORD0) * Globals[0].y;
}

